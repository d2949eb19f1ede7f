#version 120

varying vec3 v_TEXCOORD3;
varying vec3 v_TEXCOORD4;
varying vec3 v_TEXCOORD5;

void main()
{
    gl_FragData[0] = vec4(v_TEXCOORD3.y, v_TEXCOORD4.x, v_TEXCOORD5.y, 1.0);
}

