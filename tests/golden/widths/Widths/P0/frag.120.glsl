#version 120
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4(v_TEXCOORD0, 0.0, 1.0);
}

