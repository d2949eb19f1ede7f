#version 120
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

varying vec3 v_TEXCOORD3;
varying vec3 v_TEXCOORD4;
varying vec3 v_TEXCOORD5;

void main()
{
    gl_FragData[0] = vec4(v_TEXCOORD3.y, v_TEXCOORD4.x, v_TEXCOORD5.y, 1.0);
}

