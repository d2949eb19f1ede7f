#version 330
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

layout(location = 0) in vec4 a_POSITION0;
out vec2 v_TEXCOORD0;

void main()
{
    gl_Position = a_POSITION0;
    v_TEXCOORD0 = vec2(0.25, 0.75);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

