#version 120

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4(v_TEXCOORD0, 0.0, 1.0);
}

